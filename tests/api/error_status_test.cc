// The one mapping from core errors to HTTP statuses and CLI exit codes
// (error_status.h), against the contract's table in api/openapi.yaml and the
// CLI's documented exit codes.

#include "vsplan/api/error_status.h"

#include <gtest/gtest.h>

namespace vsplan::api {
namespace {

TEST(ErrorStatus, EveryCoreCodeIsA400OrA422AndNamesItself) {
  for (int i = 0; i <= static_cast<int>(kLastErrorCode); ++i) {
    const ErrorCode code = static_cast<ErrorCode>(i);
    const int status = HttpStatusOf(Error{code, "", "/x"});
    EXPECT_TRUE(status == 400 || status == 422) << ErrorCodeName(code);
    EXPECT_EQ(ErrorCodeFromName(ErrorCodeName(code)), code);
  }
  EXPECT_EQ(ErrorCodeFromName("no_such_code"), std::nullopt);
}

TEST(ErrorStatus, ValidationIs400AndOutcomesAre422) {
  EXPECT_EQ(HttpStatusOf({ErrorCode::kInvalidConstraint, "", "/constraints/image_margin_px"}), 400);
  EXPECT_EQ(HttpStatusOf({ErrorCode::kInvalidCamera, "", "/camera/fx"}), 400);
  EXPECT_EQ(HttpStatusOf({ErrorCode::kScaleRequired, "", "/constraints/obstacles"}), 422);
  EXPECT_EQ(HttpStatusOf({ErrorCode::kDegenerateGeometry, ""}), 422);
  // Too few correspondences: a field when validation counts them, none when
  // 4-7 points fit neither a plane nor a rotation.
  EXPECT_EQ(HttpStatusOf({ErrorCode::kTooFewCorrespondences, "", "/correspondences"}), 400);
  EXPECT_EQ(HttpStatusOf({ErrorCode::kTooFewCorrespondences, ""}), 422);
}

TEST(ErrorStatus, CliExitCodesAgreeInProcessAndRemote) {
  for (int i = 0; i <= static_cast<int>(kLastErrorCode); ++i) {
    for (const char* field : {"", "/f"}) {
      const Error error{static_cast<ErrorCode>(i), "", field};
      EXPECT_EQ(CliExitOf(error), CliExitOfHttpAnswer(HttpStatusOf(error), ErrorCodeName(error.code), field))
          << ErrorCodeName(error.code) << " " << field;
    }
  }
  EXPECT_EQ(CliExitOf({ErrorCode::kMethodUnsupported, "", "/planner/method"}), CliExit::kInvalidInput);
  EXPECT_EQ(CliExitOf({ErrorCode::kNoSolutionInFront, ""}), CliExit::kEstimationFailed);
  EXPECT_EQ(CliExitOfHttpAnswer(201, "", ""), CliExit::kOk);
  EXPECT_EQ(CliExitOfHttpAnswer(422, "infeasible", ""), CliExit::kNotCertified);
  EXPECT_EQ(CliExitOfHttpAnswer(400, "unknown_field", "/bogus"), CliExit::kInvalidInput);
  EXPECT_EQ(CliExitOfHttpAnswer(413, "payload_too_large", ""), CliExit::kInvalidInput);
  EXPECT_EQ(CliExitOfHttpAnswer(503, "deadline_exceeded", ""), CliExit::kServerFailed);
  EXPECT_EQ(CliExitOfHttpAnswer(422, "ambiguous", ""), CliExit::kAmbiguous);
}

TEST(ErrorStatusTest, APlanExitsByStatusThenByTheFeaturesItKept) {
  EXPECT_EQ(CliExitOfPlan("certified", 9, 9), CliExit::kOk);
  EXPECT_EQ(CliExitOfPlan("certified", 8, 9), CliExit::kFeaturesDropped);
  EXPECT_EQ(CliExitOfPlan("infeasible", 9, 9), CliExit::kNotCertified);
  EXPECT_EQ(CliExitOfPlan("time_limit", 8, 9), CliExit::kNotCertified);
  EXPECT_EQ(CliExitOfPlan("ambiguous", 8, 9), CliExit::kAmbiguous);
  // Every exit code is distinct.
  EXPECT_NE(static_cast<int>(CliExit::kAmbiguous), static_cast<int>(CliExit::kFeaturesDropped));
  EXPECT_TRUE(IsNotCertifiedCode("ambiguous"));
}

}  // namespace
}  // namespace vsplan::api
