# configure.ac for mocapidx: content-based retrieval of motion-capture data.
AC_PREREQ([2.69])
AC_INIT([mocapidx], [0.1.0], [], [mocapidx])
AC_CONFIG_SRCDIR([lib/base/npy.c])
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

# libassimp (optional): anim2bvh reads FBX, glTF, Collada ... through it.
# Found with pkg-config; --without-assimp leaves anim2bvh out.  The
# m4_ifdef keeps configure working where pkg.m4 (pkg-config) is absent.
AC_ARG_WITH([assimp],
  [AS_HELP_STRING([--without-assimp], [do not build anim2bvh (FBX/glTF/Collada -> BVH)])],
  [], [with_assimp=check])
have_assimp=no
AS_IF([test "x$with_assimp" != xno],
  [m4_ifdef([PKG_CHECK_MODULES],
     [PKG_CHECK_MODULES([ASSIMP], [assimp], [have_assimp=yes], [have_assimp=no])],
     [AC_MSG_WARN([pkg-config's autoconf macros (pkg.m4) were missing when configure was made])])
   AS_IF([test "x$have_assimp$with_assimp" = xnoyes],
     [AC_MSG_ERROR([--with-assimp: libassimp not found with pkg-config: install the Debian packages libassimp-dev and pkg-config])])])
AM_CONDITIONAL([HAVE_ASSIMP], [test "x$have_assimp" = xyes])
AS_IF([test "x$have_assimp" = xyes],
  [assimp_summary="yes (assimp $($PKG_CONFIG --modversion assimp 2>/dev/null))"],
  [test "x$with_assimp" = xno],
  [assimp_summary="no (--without-assimp): anim2bvh is not built and its tests skip"],
  [assimp_summary="no (libassimp-dev and pkg-config not found): anim2bvh is not built and its tests skip"])

AC_CONFIG_FILES([Makefile])
AC_OUTPUT

AS_ECHO(["mocapidx configured: anim2bvh (FBX, glTF, Collada through libassimp): $assimp_summary"])
