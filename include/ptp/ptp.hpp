// SPDX-License-Identifier: MIT
// ptp/ptp.hpp — umbrella header: every embedded block and the allocation-free design helpers
// (not the host plant models of ptp/sim/, which are included on their own).
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include "coefficients.hpp"
#include "compile_time.hpp"
#include "conditional_notch.hpp"
#include "design/feedforward_rows.hpp"
#include "design/fir_fit.hpp"
#include "design/frf_estimate.hpp"
#include "design/ilc_design.hpp"
#include "design/nctf_design.hpp"
#include "design/ripple_fit.hpp"
#include "dot.hpp"
#include "encoder_counter.hpp"
#include "excitation.hpp"
#include "fir.hpp"
#include "fir_increment.hpp"
#include "fixed.hpp"
#include "friction_feedforward.hpp"
#include "ilc.hpp"
#include "jump_gate.hpp"
#include "log_frame.hpp"
#include "log_ring.hpp"
#include "lookahead_queue.hpp"
#include "loop_input.hpp"
#include "mailbox.hpp"
#include "nct_table.hpp"
#include "nctf_controller.hpp"
#include "one_pole_tail.hpp"
#include "p_control.hpp"
#include "params.hpp"
#include "path_generator.hpp"
#include "periodic_generator.hpp"
#include "pi_freeze.hpp"
#include "pid_anti_windup.hpp"
#include "placement.hpp"
#include "position.hpp"
#include "position_loop.hpp"
#include "position_rate.hpp"
#include "reference.hpp"
#include "ring_buffer.hpp"
#include "ripple_feedforward.hpp"
#include "scalar.hpp"
#include "sensor_guard.hpp"
#include "sliding_mode.hpp"
#include "status.hpp"
#include "zero_phase_lowpass.hpp"

namespace ptp {

/// Every block's parameter struct, in the order of the parameter reference in docs/blocks.md
/// (ptp_params prints a table each; a template struct at a representative size). Adding a block:
/// its header above and its parameter struct here (docs/blocks.md, "Adding a block").
using AllParams = TypeList<CountScaleParams, PositionRateParams, SamplingParams, PControlParams, FirParams<7>,
                           FirIncrementParams<18>, OnePoleTailParams, FrictionFeedforwardParams,
                           RippleFeedforwardParams<64>, SlidingModeParams, IlcParams, ZeroPhaseLowpassParams,
                           SensorGuardParams, NctTableParams<256>, PiFreezeParams, ConditionalNotchParams,
                           NctfControllerParams<256>, JumpGateParams, PidAntiWindupParams, ExcitationParams,
                           PositionLoopParams>;

}  // namespace ptp
