// The sanitizers' options, compiled into every program of an ORCAMESH_SANITIZE build
// (CMakeLists.txt links this object into each target), so a service run by hand, by a test
// script or by orcamesh_launch reports the same way without any environment:
// - every ASan, LSan or UBSan finding ends the process with a non-zero exit code (UBSan because
//   -fno-sanitize-recover=undefined; ASan halts on its first error), which the tests check;
// - reports carry stack traces, and the environment's ASAN_OPTIONS / UBSAN_OPTIONS /
//   LSAN_OPTIONS still override these (the runtimes read the defaults first).
// new_delete_type_mismatch=0: Fast DDS 2.9 itself (libfastrtps, not built with the sanitizers)
// deletes a StatisticsWriterImpl of 88 bytes through ~RTPSWriter as a 56-byte object whenever a
// DataWriter is deleted (DataWriterImpl::~DataWriterImpl -> RTPSParticipantImpl::deleteUserEndpoint);
// ASan has no per-library suppression for this check, so it is off for the whole process.
// The LSan suppressions name only leaks inside third-party libraries that are not built with
// the sanitizers; a leak in orcamesh's own code is never suppressed.

extern "C" {

__attribute__((visibility("default"), used)) const char* __asan_default_options() {
  return "halt_on_error=1:detect_leaks=1:new_delete_type_mismatch=0:detect_stack_use_after_return=0:strict_string_checks=1:"
         "check_initialization_order=1";
}

__attribute__((visibility("default"), used)) const char* __ubsan_default_options() {
  return "print_stacktrace=1:halt_on_error=1";
}

// libcrypto: OpenSSL 3 objects (certificates, EC groups, BIGNUM contexts) that Fast DDS's
// PKI-DH plugin allocates for a handshake it refuses (an unknown CA, no certificate) and never
// frees (their stacks end in libcrypto's allocators, called from the security plugin). orcamesh
// calls no OpenSSL function itself.
__attribute__((visibility("default"), used)) const char* __lsan_default_suppressions() {
  return "leak:libcrypto.so\n";
}

}  // extern "C"
