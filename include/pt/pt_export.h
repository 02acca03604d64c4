/* pt_export.h - PT_API marks the functions and data of the public interface.
 *
 * The libraries are compiled with hidden visibility: a symbol is exported from the shared
 * library only when its declaration in include/pt carries PT_API. Internal functions shared
 * between the library's own files stay hidden, so a program linking ptsim cannot bind to them
 * (nor clash with them). A test checks that the exported set is exactly the declared one.
 */
#ifndef PT_EXPORT_H
#define PT_EXPORT_H

#if defined(_WIN32) || defined(__CYGWIN__)
#  if defined(PT_BUILDING_LIBRARY)
#    define PT_API __declspec(dllexport)
#  else
#    define PT_API
#  endif
#elif defined(__GNUC__) && __GNUC__ >= 4
#  define PT_API __attribute__((visibility("default")))
#else
#  define PT_API
#endif

#endif
