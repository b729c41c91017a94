// The revision job of the planning workers (api/revision_codec.h): what a
// probe's end asks (how many probes are left) and what a belief carries of a
// translating target read back as written; malformed fields named.

#include "vsplan/api/revision_codec.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace vsplan::api {
namespace {

using nlohmann::json;

json Request() {
  json correspondences = json::array();
  for (int i = 0; i < 6; ++i)
    correspondences.push_back(
        {{"initial", {100.0 + 40 * i, 120.0 + 15 * (i % 3)}}, {"desired", {110.0 + 35 * i, 200.0 - 10 * (i % 2)}}});
  return {{"camera",
           {{"model", "pinhole"}, {"fx", 400}, {"fy", 400}, {"cx", 320}, {"cy", 240}, {"width", 640}, {"height", 480}}},
          {"correspondences", correspondences},
          {"scale", {{"distance_m", 0.5}}}};
}

LoopView View(double x_m) {
  LoopView view;
  for (int i = 0; i < 6; ++i) view.pixels.emplace_back(Eigen::Vector2d(101.0 + 40 * i, 121.0));
  view.T_start_view.translation() = Eigen::Vector3d(x_m, 0.0, 0.0);
  return view;
}

KnownMotionEstimate TranslatingBelief() {
  KnownMotionEstimate belief;
  belief.metric = true;
  belief.target_translates = true;
  belief.t_start_desired = Eigen::Vector3d(0.1, -0.2, 0.4);
  for (int i = 0; i < 6; ++i) belief.points_start.emplace_back(0.05 * i, 0.02, 1.0);
  belief.inliers.assign(6, true);
  belief.metres_per_unit = 1.0;
  KnownMotionHypothesis hypothesis;
  hypothesis.refined.t_initial_desired = belief.t_start_desired;
  hypothesis.refined.points_initial = belief.points_start;
  belief.hypotheses = {hypothesis};
  KnownViewEstimate view;
  view.target_offset_m = Eigen::Vector3d(0.012, -0.004, 0.0);
  view.target_offset_sigma_m = 0.002;
  belief.views = {view};
  return belief;
}

TEST(RevisionCodecTest, AProbesEndSaysHowManyProbesAreLeft) {
  const json job = {
      {"request", Request()}, {"views", {EncodeLoopView(View(0.05)), EncodeLoopView(View(0.08))}}, {"probes_left", 1}};
  const ApiResult<NextRevisionInput> input = DecodeRevisionJob(job);
  ASSERT_TRUE(input.ok()) << input.error().front().message;
  EXPECT_EQ(input->probes_left, 1);
  ASSERT_EQ(input->views.size(), 2u);
  EXPECT_DOUBLE_EQ(input->views[1].T_start_view.translation().x(), 0.08);
  // Absent: none.
  const ApiResult<NextRevisionInput> plain = DecodeRevisionJob({{"request", Request()}, {"views", json::array()}});
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(plain->probes_left, 0);
}

TEST(RevisionCodecTest, AMalformedProbeCountIsNamed) {
  for (const json& bad : {json(-1), json(1.5), json("two"), json(11)}) {
    const ApiResult<NextRevisionInput> input =
        DecodeRevisionJob({{"request", Request()}, {"views", json::array()}, {"probes_left", bad}});
    ASSERT_FALSE(input.ok()) << bad.dump();
    EXPECT_EQ(input.error().front().pointer, "/probes_left") << bad.dump();
  }
}

TEST(RevisionCodecTest, ATranslatingBeliefSaysWhereTheTargetWent) {
  const json belief = EncodeBelief(TranslatingBelief());
  EXPECT_TRUE(belief.at("target_translates").get<bool>());
  EXPECT_DOUBLE_EQ(belief.at("target_offset_m").at(0).get<double>(), 0.012);
  EXPECT_DOUBLE_EQ(belief.at("target_offset_sigma_m").get<double>(), 0.002);
  const json job = {{"request", Request()}, {"views", {EncodeLoopView(View(0.05))}}, {"belief", belief}};
  const ApiResult<NextRevisionInput> input = DecodeRevisionJob(job);
  ASSERT_TRUE(input.ok()) << input.error().front().message;
  ASSERT_TRUE(input->belief.has_value());
  EXPECT_TRUE(input->belief->target_translates);
  // A still belief says so, with no offset.
  KnownMotionEstimate still = TranslatingBelief();
  still.target_translates = false;
  const json encoded = EncodeBelief(still);
  EXPECT_FALSE(encoded.at("target_translates").get<bool>());
  EXPECT_TRUE(encoded.at("target_offset_m").is_null());
}

}  // namespace
}  // namespace vsplan::api
