# Helper for include_depth.mi: link 24 of a chain of 64 includes.
$include "d25.inc"
