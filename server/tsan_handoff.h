#ifndef EVROUTE_SERVER_TSAN_HANDOFF_H_
#define EVROUTE_SERVER_TSAN_HANDOFF_H_

// gRPC hands a reactor from the thread that created it to the threads that later call its On*()
// methods (OnCancel on an executor thread, for instance) through locks and atomics inside
// Debian's libgrpc, which is not built with ThreadSanitizer, so TSan cannot see that order and
// reports the reactor's own fields as races. These two calls state it: Release when the reactor
// is ready to be handed over, Acquire at the top of a callback. They compile to nothing outside
// a TSan build (scripts/sanitize thread).

#if defined(__SANITIZE_THREAD__)
#include <sanitizer/tsan_interface.h>
#endif

namespace evr::server {

inline void TsanHandoffRelease([[maybe_unused]] void* reactor) {
#if defined(__SANITIZE_THREAD__)
  __tsan_release(reactor);
#endif
}

inline void TsanHandoffAcquire([[maybe_unused]] void* reactor) {
#if defined(__SANITIZE_THREAD__)
  __tsan_acquire(reactor);
#endif
}

}  // namespace evr::server

#endif  // EVROUTE_SERVER_TSAN_HANDOFF_H_
