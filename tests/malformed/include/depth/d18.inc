# Helper for include_depth.mi: link 18 of a chain of 64 includes.
$include "d19.inc"
