#pragma once
// `vsplan show PLAN.json --svg FILE [--view image|path|both]`: draws a plan
// (the JSON `vsplan plan` writes, plan_codec.h) as the SVG of plan_plot.h,
// offline; the same picture as the service's GET /v1/plans/{id}/plot.svg.
//
// PLAN.json "-" reads standard input; FILE "-" writes standard output. The
// view defaults to both panels.
//
// Exit codes (as the other commands): 0 written, 1 I/O error (the plan cannot
// be read or the SVG not written), 2 usage error, 3 invalid input (not JSON,
// or not a plan: a JSON object with a string "status" and an object
// "camera"); errors on stderr as {"code", "field", "message", "errors"}
// (json_error.h) or {"code", "message"}.

// argv as main() receives it: argv[1] is "show", the arguments follow.
int RunShow(int argc, char** argv);
