#pragma once
// The v1 HTTP routes of vsplan-server (contract: api/openapi.yaml)
// registered on a cpp-httplib server: plans, their plots, health, readiness,
// metrics and the OpenAPI document. Handlers are thin: decoding and encoding
// are api's, planning runs in the WorkerPool.

#include <httplib.h>

#include <string>

#include "execution_routes.h"
#include "metrics.h"
#include "plan_store.h"
#include "server_options.h"
#include "worker_pool.h"

namespace vsplan::service {

class HttpService {
 public:
  // `executions` may be null (no execution routes).
  HttpService(const ServerOptions& options, WorkerPool& pool, PlanStore& store, Metrics& metrics,
              ExecutionRoutes* executions = nullptr);
  // Routes, error handlers, the request log and the socket settings.
  void Register(httplib::Server& server);

 private:
  void PostPlan(const httplib::Request& request, httplib::Response& response);
  void GetPlan(const httplib::Request& request, httplib::Response& response);
  void GetPlot(const httplib::Request& request, httplib::Response& response);
  void GetReady(const httplib::Request& request, httplib::Response& response);
  void GetMetrics(const httplib::Request& request, httplib::Response& response);
  void AnswerWorker(const std::string& answer, httplib::Response& response);
  void Log(const httplib::Request& request, const httplib::Response& response);

  const ServerOptions& options_;
  WorkerPool& pool_;
  PlanStore& store_;
  Metrics& metrics_;
  ExecutionRoutes* executions_;
};

// The OpenAPI document, embedded at build time from api/openapi.yaml.
extern const char* const kOpenApiYaml;

}  // namespace vsplan::service
