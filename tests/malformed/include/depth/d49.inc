# Helper for include_depth.mi: link 49 of a chain of 64 includes.
$include "d50.inc"
