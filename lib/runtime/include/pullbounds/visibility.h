#pragma once
/// \file
/// The runtime library is built with hidden visibility: its internal helpers
/// (HDF5 codec, digest, option rules, box QP, integrator) and the Eigen and
/// HDF5 code it instantiates stay private. Every public header wraps its
/// declarations in PULLBOUNDS_PUBLIC_BEGIN / PULLBOUNDS_PUBLIC_END, so that
/// these, and only these, are exported (`nm -DC libpullbounds_runtime.so`).
#if defined(__GNUC__) || defined(__clang__)
#define PULLBOUNDS_PUBLIC_BEGIN _Pragma("GCC visibility push(default)")
#define PULLBOUNDS_PUBLIC_END _Pragma("GCC visibility pop")
#else
#define PULLBOUNDS_PUBLIC_BEGIN
#define PULLBOUNDS_PUBLIC_END
#endif
