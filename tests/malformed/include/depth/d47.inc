# Helper for include_depth.mi: link 47 of a chain of 64 includes.
$include "d48.inc"
