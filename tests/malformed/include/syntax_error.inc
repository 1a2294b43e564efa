# Helper for include_error_location.mi.
camera "cam"
  resolution 64 x
end camera
