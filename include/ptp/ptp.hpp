// SPDX-License-Identifier: MIT
// ptp/ptp.hpp — umbrella header: every embedded block and the allocation-free design helpers
// (not the host plant models of ptp/sim/, which are included on their own). The folders are
// layers, each including only those above it in this list (ctest `header_layers`, docs/blocks.md).
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

// core: numbers, parameters, status, containers, placement
#include "core/coefficients.hpp"
#include "core/compile_time.hpp"
#include "core/dot.hpp"
#include "core/fixed.hpp"
#include "core/params.hpp"
#include "core/placement.hpp"
#include "core/ring_buffer.hpp"
#include "core/scalar.hpp"
#include "core/status.hpp"

// axis: absolute positions in counts, the encoder, references generated on the target
#include "axis/encoder_counter.hpp"
#include "axis/path_generator.hpp"
#include "axis/periodic_generator.hpp"
#include "axis/position.hpp"
#include "axis/position_rate.hpp"
#include "axis/reference.hpp"

// runtime: between the interrupt and the main loop
#include "runtime/log_frame.hpp"
#include "runtime/log_ring.hpp"
#include "runtime/mailbox.hpp"

// machine: the sensor's guard, the excitation that identifies the machine
#include "machine/excitation.hpp"
#include "machine/sensor_guard.hpp"

// loop: the look-ahead queue, the block contract and the composer
#include "loop/lookahead_queue.hpp"
#include "loop/loop_input.hpp"
#include "loop/position_loop.hpp"

// paper1: point-to-point control with look-ahead (Wu, Xiong, Lee, Ding)
#include "paper1/fir.hpp"
#include "paper1/fir_increment.hpp"
#include "paper1/friction_feedforward.hpp"
#include "paper1/ilc.hpp"
#include "paper1/one_pole_tail.hpp"
#include "paper1/p_control.hpp"
#include "paper1/ripple_feedforward.hpp"
#include "paper1/sliding_mode.hpp"
#include "paper1/zero_phase_lowpass.hpp"

// paper2: NCTF control (Sato, Maeda) and its PID baseline
#include "paper2/conditional_notch.hpp"
#include "paper2/jump_gate.hpp"
#include "paper2/nct_table.hpp"
#include "paper2/nctf_controller.hpp"
#include "paper2/pi_freeze.hpp"
#include "paper2/pid_anti_windup.hpp"

// design: the allocation-free design procedures
#include "design/feedforward_rows.hpp"
#include "design/fir_fit.hpp"
#include "design/frf_estimate.hpp"
#include "design/ilc_design.hpp"
#include "design/nctf_design.hpp"
#include "design/ripple_fit.hpp"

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
