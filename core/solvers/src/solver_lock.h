#pragma once
// Process-wide locks around the two solvers that are not thread-safe
// (docs/dependencies.md §3.1–3.2): Ipopt 3.11.9 with MUMPS crashes when two
// threads solve at once, and CSDP keeps static work arrays. Every call into
// either library holds its lock; the rest of core is reentrant. A caller that
// wants parallel plans runs them in separate processes.

#include <mutex>

namespace vsplan {

std::mutex& IpoptMutex();
std::mutex& CsdpMutex();

}  // namespace vsplan
