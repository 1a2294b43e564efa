# Helper for include_depth.mi: link 60 of a chain of 64 includes.
$include "d61.inc"
