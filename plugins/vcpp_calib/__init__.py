"""vcpp_calib: kinematic calibration of arms (local POE + Gaussian-process residual with payload)."""

import vcpp


@vcpp.hookimpl
def vcpp_register_commands(register):
    register.lazy("calibrate", "vcpp_calib.command:CalibrateCommand",
                  help='calibrate an arm (POE + GP residual) from measured poses, or simulate data')
