# Helper for include_depth.mi: link 20 of a chain of 64 includes.
$include "d21.inc"
