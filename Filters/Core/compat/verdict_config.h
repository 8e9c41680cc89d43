#pragma once
// Debian 12's paraview-dev ships verdict.h without the verdict_config.h it includes.
// This stand-in is used only when the real one is missing (see Filters/CMakeLists.txt):
// ParaView's verdict is a shared library (libvtkverdict-pv5.11.so).
#define VERDICT_SHARED_LIB
#define VERDICT_VERSION 140
