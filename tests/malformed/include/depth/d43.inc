# Helper for include_depth.mi: link 43 of a chain of 64 includes.
$include "d44.inc"
