# Helper for include_cycle.mi: includes it back.
camera "cam" end camera
$include "../include_cycle.mi"
