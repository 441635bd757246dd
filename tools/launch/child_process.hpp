#pragma once
// Starting one node: fork and exec in its own process group, output on pipes, tied to the launcher's life.
#include <sys/types.h>

#include "dtrrt/expected.hpp"
#include "launch_plan.hpp"

namespace dtrrt::launch {

struct Child {
  pid_t pid = -1;   // also the id of the node's process group
  int out_fd = -1;  // read ends, non-blocking, close-on-exec
  int err_fd = -1;
};

// Starts the node with stdin on /dev/null, the launcher's environment plus node.env, the default disposition
// for every signal and an empty signal mask. It gets SIGKILL if the launcher dies (PR_SET_PDEATHSIG), as a
// backstop. Fails, naming the reason, when exec fails (the node never ran).
Expected<Child> spawnChild(const PlannedNode& node);

// Sends sig to the node's whole process group (its children too); false when the group is gone.
bool signalGroup(pid_t pgid, int sig);

// True while any process of the group still exists.
bool groupAlive(pid_t pgid);

// "exit code 3", "signal 9 (Killed)".
std::string describeStatus(int wait_status);

// The launcher's exit code for a node's wait status: its code, or 128 + signal.
int exitCodeOf(int wait_status);

}  // namespace dtrrt::launch
