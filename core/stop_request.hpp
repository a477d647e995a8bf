#pragma once
/// @file Cooperative stop of long runs on SIGINT / SIGTERM.
///
/// Commands that can stop cleanly install the handlers (installStopHandlers()) once their input is
/// checked; the others keep the default action (a signal ends them; they write nothing partial). Long loops of the
/// libraries ask stopRequested() between units of work (bench: between problems; training: between updates; experiment:
/// between runs), finish the unit at hand and return what they have; the command then writes it marked incomplete (and
/// a final checkpoint when training) and exits with stoppedExitCode() (128 + the signal, the shell's convention). The
/// first signal only sets the flag and restores the default action, so a second one ends the process at once.

namespace gmaponet::core {

/// SIGINT and SIGTERM set the stop flag (once; see above).
void installStopHandlers();
/// True once a stop was requested (by a signal or requestStop()).
bool stopRequested();
/// The signal that requested the stop, 0 when none.
int stopSignal();
/// Requests a stop as if `signal` had arrived (tests; callers that stop a run programmatically).
void requestStop(int signal);
/// Clears the flag (tests).
void clearStopRequest();
/// "SIGINT", "SIGTERM", "another signal", or "none" when no stop was requested.
const char* stopSignalName();
/// 128 + the signal of the stop request (130 for SIGINT, 143 for SIGTERM).
int stoppedExitCode();

}  // namespace gmaponet::core
