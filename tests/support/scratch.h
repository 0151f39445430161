#pragma once

#include <string>

namespace hil::test {

// Where a test process writes its files: $TMPDIR (else /tmp)/hil-test-<pid>-<what>.
// Everything under that prefix is removed once the process's tests have all passed, and
// kept for reading when one failed or HIL_KEEP_TEST_FILES is set. scripts/test.sh runs
// the suite in a TMPDIR of its own and fails a green suite that leaves files behind.
std::string scratchPath(const std::string& what);

}  // namespace hil::test
