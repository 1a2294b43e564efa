# Helper for include_depth.mi: link 23 of a chain of 64 includes.
$include "d24.inc"
