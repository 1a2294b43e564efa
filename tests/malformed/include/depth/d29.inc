# Helper for include_depth.mi: link 29 of a chain of 64 includes.
$include "d30.inc"
