# Helper for include_depth.mi: link 48 of a chain of 64 includes.
$include "d49.inc"
