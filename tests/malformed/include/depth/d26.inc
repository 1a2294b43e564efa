# Helper for include_depth.mi: link 26 of a chain of 64 includes.
$include "d27.inc"
