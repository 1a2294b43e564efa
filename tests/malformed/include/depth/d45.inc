# Helper for include_depth.mi: link 45 of a chain of 64 includes.
$include "d46.inc"
