# Helper for include_depth.mi: link 17 of a chain of 64 includes.
$include "d18.inc"
