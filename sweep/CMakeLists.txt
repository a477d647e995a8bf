# Sweeps as units of work: fingerprints, shards, unit folders committed in one rename, merge of
# shard outputs. Used by the benchmark (pipeline/) and the study (study/).
add_library(gmaponet_sweep
  sweep.cpp
)
add_library(gmaponet::sweep ALIAS gmaponet_sweep)
target_link_libraries(gmaponet_sweep PUBLIC gmaponet::core nlohmann_json::nlohmann_json PRIVATE gmaponet::build_info)
gmaponet_warnings(gmaponet_sweep)
