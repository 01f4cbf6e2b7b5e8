// Carries the precompiled headers that the layer libraries and the tests reuse
// (see cmake/StrataTargets.cmake); it defines nothing itself.
