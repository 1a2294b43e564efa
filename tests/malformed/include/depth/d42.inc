# Helper for include_depth.mi: link 42 of a chain of 64 includes.
$include "d43.inc"
