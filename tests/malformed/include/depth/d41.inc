# Helper for include_depth.mi: link 41 of a chain of 64 includes.
$include "d42.inc"
