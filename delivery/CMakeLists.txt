# Logistics delivery end to end: routing instances and runs (CVRPLIB, Solomon), the solve (routes ->
# legs -> sorties -> deconflicted schedule -> mission files) and its reports.
add_library(gmaponet_delivery
  delivery.cpp
  delivery_report.cpp
  fleet.cpp
  flown.cpp
  routing.cpp
  sortie.cpp
)
add_library(gmaponet::delivery ALIAS gmaponet_delivery)
target_link_libraries(gmaponet_delivery PUBLIC gmaponet::pipeline gmaponet::sim gmaponet::traffic gmaponet::logistics gmaponet::opt
                                               gmaponet::baselines gmaponet::core)
gmaponet_warnings(gmaponet_delivery)
