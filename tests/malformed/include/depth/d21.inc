# Helper for include_depth.mi: link 21 of a chain of 64 includes.
$include "d22.inc"
