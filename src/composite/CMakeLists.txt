# Compositing across ranks, one file per strategy; part of the core library
# because it only talks to the abstract vismo::Communicator.
target_sources(vismo PRIVATE
  binary_swap.cpp
  block_cache.cpp
  communicator.cpp
  composite_layers.cpp
  direct_send.cpp
  pieces.cpp
  radix_k.cpp
  render_distributed.cpp
  sparse_composite.cpp
  sparse_image.cpp)
