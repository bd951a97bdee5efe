// Umbrella header: the whole public API of lpvimo that needs neither PCL nor OpenCV.
#pragma once

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/se3.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/core/time.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "lpvimo/version.hpp"
