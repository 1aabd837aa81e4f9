// Force-included first into every C++ file of a GCC TSan build (cmake/Sanitizers.cmake).
//
// protobuf 3.21's map_field.h gives MapFieldBase two extra members (seq1_, seq2_, a TSan aid)
// when __SANITIZE_THREAD__ is defined, which GCC's -fsanitize=thread does. Debian's libprotobuf
// is built without TSan, so its code and ours disagree on where every later member of a map
// field lies: the library's JSON parser fills a google.protobuf.Struct (or any message with a
// map field) that our inline Map code then reads at the wrong offsets, and crashes. Including
// the header once here with the macro hidden gives our code the library's layout; the include
// guard keeps every later #include of it from seeing the macro. Clang's TSan does not define
// the macro, so it needs none of this.
#ifndef EVR_TESTS_SANITIZE_PROTOBUF_TSAN_ABI_H_
#define EVR_TESTS_SANITIZE_PROTOBUF_TSAN_ABI_H_

#pragma push_macro("__SANITIZE_THREAD__")
#undef __SANITIZE_THREAD__
#include <google/protobuf/map_field.h>
#pragma pop_macro("__SANITIZE_THREAD__")

#endif  // EVR_TESTS_SANITIZE_PROTOBUF_TSAN_ABI_H_
