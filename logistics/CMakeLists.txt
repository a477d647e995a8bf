add_library(gmaponet_logistics
  cvrplib.cpp
  delivery.cpp
  router.cpp
  vrp.cpp
)
add_library(gmaponet::logistics ALIAS gmaponet_logistics)
target_link_libraries(gmaponet_logistics PUBLIC gmaponet::core)
gmaponet_warnings(gmaponet_logistics)
