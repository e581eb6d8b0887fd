// SIGINT and SIGTERM during a training loop: the handler only sets a flag, which the loop
// polls between steps, so that the step in flight finishes and a checkpoint is written.
#pragma once

namespace ptn::run {

// Installs the handler for SIGINT and SIGTERM.
void catch_stop_signals();
// Whether either signal has arrived since the process started.
bool stop_requested();

}  // namespace ptn::run
