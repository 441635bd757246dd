# The fleet's world: the hall as mapped. The other robots are added by their simulators (fleet_topic).
map: ../maps/hall.map.yaml
