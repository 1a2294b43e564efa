# Helper for include_depth.mi: link 63 of a chain of 64 includes.
$include "d64.inc"
