// ptp/ptp.hpp — umbrella header: every embedded block of ptp (not the host-only sim/ models).
#pragma once

#include "fixed.hpp"
#include "ring_buffer.hpp"
#include "scalar.hpp"
#include "status.hpp"
