# Helper for include_depth.mi: link 40 of a chain of 64 includes.
$include "d41.inc"
