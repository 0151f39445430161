# The ABDOB of planar_2link_abdob.yaml with the horizontal plane's gains and gravity.
based_on: [planar_2link_abdob.yaml, planar_2link_cartesian_pd_horizontal.yaml]
law: abdob
