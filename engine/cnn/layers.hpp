// The layer kernels of shaders/cnn/ and their CPU references, one driver class per kernel in a
// file of the kernel's name (cnn/conv2d.hpp drives shaders/cnn/conv2d*.comp, ...). A driver
// builds its pipeline and uploads its weights up front and only records into a stream it does
// not own. Tensors are NCHW float32 views into buffers (cnn/layer_support.hpp).
#pragma once

#include "cnn/argmax.hpp"
#include "cnn/conv2d.hpp"
#include "cnn/conv_transpose.hpp"
#include "cnn/eltwise.hpp"
#include "cnn/layer_support.hpp"
#include "cnn/max_pool.hpp"
#include "cnn/preprocess.hpp"
#include "cnn/softmax.hpp"
#include "cnn/winograd.hpp"
