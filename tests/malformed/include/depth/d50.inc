# Helper for include_depth.mi: link 50 of a chain of 64 includes.
$include "d51.inc"
