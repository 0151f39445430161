#pragma once
// Session isolation (issue 18): the lease holder's feedback delay while session clients
// pipeline the heaviest reads they may send, in lockstep and in realtime, and the
// daemon's memory under clients that never read.
#include <string>

namespace hil::bench {

// The markdown section for RESULTS.md.
std::string sessionIsolation(int lockstep_cycles, int realtime_s);
// A session client process: keeps `depth` ground-truth pages in flight and reads every
// reply until SIGTERM; with `silent`, sends `requests` of them and never reads.
int runSessionClient(const std::string& endpoint, int depth, bool silent, int requests);

}  // namespace hil::bench
