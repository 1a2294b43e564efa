# Helper for include_depth.mi: link 34 of a chain of 64 includes.
$include "d35.inc"
