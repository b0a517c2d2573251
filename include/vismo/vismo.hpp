// Everything a simulation needs to call vismo::render().
#pragma once

#include "vismo/camera.hpp"
#include "vismo/error.hpp"
#include "vismo/colormap.hpp"
#include "vismo/field.hpp"
#include "vismo/field_set.hpp"
#include "vismo/image.hpp"
#include "vismo/image_io.hpp"
#include "vismo/render.hpp"
#include "vismo/scene.hpp"
#include "vismo/stats.hpp"
#include "vismo/transfer_function.hpp"
#include "vismo/version.hpp"
