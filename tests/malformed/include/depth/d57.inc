# Helper for include_depth.mi: link 57 of a chain of 64 includes.
$include "d58.inc"
