// SPDX-License-Identifier: MIT
// The check of a count image's kernel (bench/kernels.hpp, K::verify(): its blocks against a plain
// reference loop, on the target), built with -DPTP_KERNEL=k_<name> -DPTP_VERIFY=1 next to
// block_probe.cpp for the kernels examples/firmware/CMakeLists.txt lists in PTP_FW_VERIFIED.
#include "../../../bench/kernels.hpp"
#include "../support/platform.hpp"

#if !defined(PTP_KERNEL)
#error "build with -DPTP_KERNEL=k_<name> (examples/firmware/CMakeLists.txt does)"
#endif

unsigned ptp_kernel_verify();
unsigned ptp_kernel_verify() { return ptp_bench::PTP_KERNEL<fw::Scalar>::verify(); }
