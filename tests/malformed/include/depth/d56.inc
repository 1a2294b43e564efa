# Helper for include_depth.mi: link 56 of a chain of 64 includes.
$include "d57.inc"
