# Helper for include_depth.mi: link 28 of a chain of 64 includes.
$include "d29.inc"
