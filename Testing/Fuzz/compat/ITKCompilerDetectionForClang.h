// Force-included in the fuzz build only (clang): Debian's ITK 5.2 ships its compiler-feature header
// generated for GCC alone (any other compiler hits "#error Unsupported compiler"). Clang 14 implements every
// C++ feature that header tests, so it is read here as if by GCC 12 and the compiler's macros are restored
// after; ITK's own include of it is then a no-op (its include guard). Files without ITK see nothing.
#if __has_include(<itk_compiler_detection.h>)
#pragma push_macro("__clang__")
#pragma push_macro("__GNUC__")
#pragma push_macro("__GNUC_MINOR__")
#undef __clang__
#undef __GNUC__
#undef __GNUC_MINOR__
#define __GNUC__ 12
#define __GNUC_MINOR__ 2
#include <itk_compiler_detection.h>
#pragma pop_macro("__GNUC_MINOR__")
#pragma pop_macro("__GNUC__")
#pragma pop_macro("__clang__")
#endif
