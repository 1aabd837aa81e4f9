#ifndef EVROUTE_SERVER_TERMINATION_SIGNALS_H_
#define EVROUTE_SERVER_TERMINATION_SIGNALS_H_

#include <pthread.h>
#include <signal.h>

namespace evr::server {

// Blocks SIGINT and SIGTERM in the calling thread and every thread it starts afterwards, so that
// only WaitForTerminationSignal sees them (OSRM's way). Call it before any thread starts.
inline sigset_t BlockTerminationSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

// Returns the signal number once one of `signals` arrives.
inline int WaitForTerminationSignal(const sigset_t& signals) {
  int signal_number = 0;
  sigwait(&signals, &signal_number);
  return signal_number;
}

}  // namespace evr::server

#endif  // EVROUTE_SERVER_TERMINATION_SIGNALS_H_
