// SPDX-License-Identifier: MIT
// ptp/ptp.hpp — umbrella header: every embedded block and the allocation-free design helpers
// (not the host plant models of ptp/sim/, which are included on their own).
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include "compile_time.hpp"
#include "conditional_notch.hpp"
#include "cx_math.hpp"
#include "design/fir_fit.hpp"
#include "design/ilc_design.hpp"
#include "design/nctf_design.hpp"
#include "fir.hpp"
#include "fir_increment.hpp"
#include "fixed.hpp"
#include "ilc.hpp"
#include "log_frame.hpp"
#include "log_ring.hpp"
#include "lookahead_queue.hpp"
#include "mailbox.hpp"
#include "mirrored_ring.hpp"
#include "nct_table.hpp"
#include "nctf_controller.hpp"
#include "one_pole_tail.hpp"
#include "p_control.hpp"
#include "params.hpp"
#include "pi_freeze.hpp"
#include "pid_anti_windup.hpp"
#include "placement.hpp"
#include "position_loop.hpp"
#include "reference.hpp"
#include "ring_buffer.hpp"
#include "scalar.hpp"
#include "sensor_guard.hpp"
#include "shift_line.hpp"
#include "sliding_mode.hpp"
#include "status.hpp"
#include "zero_phase_lowpass.hpp"
