# Helper for include_depth.mi: link 53 of a chain of 64 includes.
$include "d54.inc"
