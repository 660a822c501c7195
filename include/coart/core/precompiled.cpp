// coart::precompiled: how the library was built (core/error.hpp): a program that links it must
// be built the same way, or it does not link.
#include <coart/core/error.hpp>

#ifdef COART_ENABLE_ASSERTS
int coart::detail::precompiled_built_with_asserts() { return 1; }
#else
int coart::detail::precompiled_built_without_asserts() { return 0; }
#endif
