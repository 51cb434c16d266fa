# configure.ac for mocapidx: content-based retrieval of motion-capture data.
AC_PREREQ([2.69])
AC_INIT([mocapidx], [0.1.0], [], [mocapidx])
AC_CONFIG_SRCDIR([lib/npy.c])
# The date the man pages carry on their .TH line: the release date of the
# version above (bump both together).
AC_SUBST([MAN_DATE], [2026-12-15])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_HEADERS([config.h])
AM_INIT_AUTOMAKE([-Wall -Werror -Wno-portability foreign subdir-objects color-tests parallel-tests 1.14])
AM_SILENT_RULES([yes])

AC_PROG_CC
AM_PROG_AR
AC_PROG_RANLIB

# libm explicitly: clang turns the usual probe into a builtin that links without it.
AC_CHECK_LIB([m], [cos])
# Threads: the index reader checks a large index's CRC on two cores.
AC_SEARCH_LIBS([pthread_create], [pthread])

# zlib: gzip input everywhere, CRC-32 in the index.
AC_CHECK_HEADER([zlib.h], [],
  [AC_MSG_ERROR([zlib.h not found: install the Debian package zlib1g-dev])])
AC_CHECK_LIB([z], [gzdopen], [],
  [AC_MSG_ERROR([libz not found: install the Debian package zlib1g-dev])])

# GSL: SVD/eigenproblems and random numbers.
AC_CHECK_HEADER([gsl/gsl_linalg.h], [],
  [AC_MSG_ERROR([GSL headers not found: install the Debian package libgsl-dev])])
AC_CHECK_LIB([gslcblas], [cblas_dgemm], [],
  [AC_MSG_ERROR([libgslcblas not found: install the Debian package libgsl-dev])])
AC_CHECK_LIB([gsl], [gsl_linalg_SV_decomp], [],
  [AC_MSG_ERROR([libgsl not found: install the Debian package libgsl-dev])])

# bats-core runs the test suite; make check fails with a clear message without it.
AC_PATH_PROG([BATS], [bats], [no])
AS_IF([test "x$BATS" = xno],
  [AC_MSG_WARN([bats not found: 'make check' needs the Debian package bats])
   BATS='$(SHELL) -c "echo bats not found: install the Debian package bats >&2; exit 1" bats'])

# clang with libFuzzer builds the fuzz harnesses (make fuzz) when present.
AC_PATH_PROG([CLANG], [clang], [no])
AM_CONDITIONAL([HAVE_CLANG], [test "x$CLANG" != xno])

AC_CONFIG_FILES([Makefile])
AC_OUTPUT
