# The Kolding-Aalborg flight of 004 (section 3): a Penguin C flying about 180 km BVLOS from
# north of Kolding to west of Aalborg, Denmark, along the original and the modified path of 004
# Table 5 (68 waypoints each, altitudes AGL). Parameters: 004 Tables 2-4 (vehicle "Penguin C" of
# the catalogue; wind and event rates below). The population layer is SYNTHETIC (see
# kolding_aalborg/README.md): towns where 004 names them, villages where the modified path turns
# away from the original, farms elsewhere. Written by kolding_aalborg/make_kolding_aalborg.py.
format: riskplan-mission/1
name: Kolding-Aalborg (004)
reference: {lat_deg: 56.3, lon_deg: 9.64, alt_m: 0}
vehicle: Penguin C
layers:
  crs: local
  population: {file: kolding_aalborg/population.asc, units: people_per_cell}
# 004 Table 3: speed N(7, 3) m/s, direction N(0.44, 0.17) rad towards (psi, ccw from east).
wind: {from_deg: 244.7899, from_std_deg: 9.7403, speed_mps: 7, speed_std_mps: 3}
# 004 Table 4: 1/125, 1/150, 1/100 and 1/200 events per flight hour.
failure_rates_per_h: {ballistic: 0.008, glide: 0.0066666666666667, parachute: 0.01, flyaway: 0.005}
start: {lat_deg: 55.554545030296, lon_deg: 9.479322401507, altitude_m: 20, heading_deg: 275}
altitude_limits: {min_agl_m: 0, max_agl_m: 150}
seed: 4
trajectories:
  - name: original
    waypoints:
      - {lat_deg: 55.554545030296, lon_deg: 9.479322401507, altitude_m: 20}
      - {lat_deg: 55.554680578851, lon_deg: 9.476749600627, altitude_m: 40}
      - {lat_deg: 55.556493899011, lon_deg: 9.472955222674, altitude_m: 60}
      - {lat_deg: 55.560772780031, lon_deg: 9.469421045602, altitude_m: 80}
      - {lat_deg: 55.571128233980, lon_deg: 9.467951534842, altitude_m: 100}
      - {lat_deg: 55.580554097762, lon_deg: 9.477530540320, altitude_m: 100}
      - {lat_deg: 55.595347595425, lon_deg: 9.475706907721, altitude_m: 100}
      - {lat_deg: 55.609464552686, lon_deg: 9.467568767644, altitude_m: 100}
      - {lat_deg: 55.622126964138, lon_deg: 9.457714905384, altitude_m: 100}
      - {lat_deg: 55.640033838008, lon_deg: 9.450405736055, altitude_m: 100}
      - {lat_deg: 55.653584519126, lon_deg: 9.455903118340, altitude_m: 100}
      - {lat_deg: 55.671544872137, lon_deg: 9.462502164140, altitude_m: 100}
      - {lat_deg: 55.690793023267, lon_deg: 9.452169109227, altitude_m: 110}
      - {lat_deg: 55.697841276171, lon_deg: 9.451795763291, altitude_m: 130}
      - {lat_deg: 55.705155424780, lon_deg: 9.452008039724, altitude_m: 150}
      - {lat_deg: 55.713342716316, lon_deg: 9.452635295842, altitude_m: 130}
      - {lat_deg: 55.718737589467, lon_deg: 9.453860786061, altitude_m: 110}
      - {lat_deg: 55.724870646620, lon_deg: 9.458778087963, altitude_m: 100}
      - {lat_deg: 55.736882932082, lon_deg: 9.458950488854, altitude_m: 100}
      - {lat_deg: 55.754978057789, lon_deg: 9.456697504419, altitude_m: 100}
      - {lat_deg: 55.766389861392, lon_deg: 9.457419201889, altitude_m: 100}
      - {lat_deg: 55.783061055668, lon_deg: 9.463099739267, altitude_m: 100}
      - {lat_deg: 55.796311267866, lon_deg: 9.471218257102, altitude_m: 100}
      - {lat_deg: 55.809546318692, lon_deg: 9.481585537150, altitude_m: 100}
      - {lat_deg: 55.826623171859, lon_deg: 9.489901805754, altitude_m: 100}
      - {lat_deg: 55.842014846903, lon_deg: 9.487857577784, altitude_m: 70}
      - {lat_deg: 55.850530209601, lon_deg: 9.487860863523, altitude_m: 70}
      - {lat_deg: 55.867137492954, lon_deg: 9.485695418246, altitude_m: 100}
      - {lat_deg: 55.881305880608, lon_deg: 9.482237070355, altitude_m: 100}
      - {lat_deg: 55.899312437586, lon_deg: 9.479473303976, altitude_m: 100}
      - {lat_deg: 55.942643730522, lon_deg: 9.469745001365, altitude_m: 100}
      - {lat_deg: 55.969530410357, lon_deg: 9.479280816704, altitude_m: 40}
      - {lat_deg: 56.017601083823, lon_deg: 9.466256699438, altitude_m: 40}
      - {lat_deg: 56.057808129637, lon_deg: 9.480695780839, altitude_m: 40}
      - {lat_deg: 56.090264077707, lon_deg: 9.508752252898, altitude_m: 40}
      - {lat_deg: 56.115225760456, lon_deg: 9.536264547242, altitude_m: 100}
      - {lat_deg: 56.146749328129, lon_deg: 9.541634146861, altitude_m: 120}
      - {lat_deg: 56.155659416951, lon_deg: 9.542015090368, altitude_m: 120}
      - {lat_deg: 56.167188110346, lon_deg: 9.541514910841, altitude_m: 120}
      - {lat_deg: 56.177444408361, lon_deg: 9.542412101968, altitude_m: 120}
      - {lat_deg: 56.196028064574, lon_deg: 9.542890432537, altitude_m: 100}
      - {lat_deg: 56.225366530587, lon_deg: 9.523635840514, altitude_m: 100}
      - {lat_deg: 56.249117014960, lon_deg: 9.543181285937, altitude_m: 100}
      - {lat_deg: 56.283498377364, lon_deg: 9.583744503554, altitude_m: 100}
      - {lat_deg: 56.299891685624, lon_deg: 9.582816893589, altitude_m: 100}
      - {lat_deg: 56.317290167629, lon_deg: 9.588831148520, altitude_m: 100}
      - {lat_deg: 56.332442655605, lon_deg: 9.584268393221, altitude_m: 100}
      - {lat_deg: 56.345701312115, lon_deg: 9.595420808242, altitude_m: 100}
      - {lat_deg: 56.369226580481, lon_deg: 9.590604318891, altitude_m: 100}
      - {lat_deg: 56.409898900464, lon_deg: 9.568224728466, altitude_m: 100}
      - {lat_deg: 56.467584399225, lon_deg: 9.567370972179, altitude_m: 100}
      - {lat_deg: 56.521781127382, lon_deg: 9.566187195270, altitude_m: 100}
      - {lat_deg: 56.581812248122, lon_deg: 9.583664030196, altitude_m: 100}
      - {lat_deg: 56.650079997414, lon_deg: 9.604148586681, altitude_m: 100}
      - {lat_deg: 56.695438580383, lon_deg: 9.606018831192, altitude_m: 100}
      - {lat_deg: 56.732806256253, lon_deg: 9.627111567328, altitude_m: 100}
      - {lat_deg: 56.827334617828, lon_deg: 9.674385020774, altitude_m: 100}
      - {lat_deg: 56.900797285025, lon_deg: 9.695550478188, altitude_m: 100}
      - {lat_deg: 56.947371874912, lon_deg: 9.698767611715, altitude_m: 100}
      - {lat_deg: 56.981525482529, lon_deg: 9.723820847486, altitude_m: 100}
      - {lat_deg: 56.993511801990, lon_deg: 9.761587953247, altitude_m: 80}
      - {lat_deg: 56.991051020372, lon_deg: 9.816935870554, altitude_m: 60}
      - {lat_deg: 56.995523555285, lon_deg: 9.840415594179, altitude_m: 60}
      - {lat_deg: 57.001745474616, lon_deg: 9.853392191806, altitude_m: 40}
      - {lat_deg: 57.014167025759, lon_deg: 9.853595038740, altitude_m: 40}
      - {lat_deg: 57.023354417254, lon_deg: 9.849206649568, altitude_m: 40}
      - {lat_deg: 57.034709513318, lon_deg: 9.848430778663, altitude_m: 20}
      - {lat_deg: 57.043000539486, lon_deg: 9.855678708563, altitude_m: 0}
    airspeed_mps: 21
    turn_rate_deg_s: 20
  - name: modified
    waypoints:
      - {lat_deg: 55.554545030296, lon_deg: 9.479322401507, altitude_m: 20}
      - {lat_deg: 55.554680578851, lon_deg: 9.476749600627, altitude_m: 40}
      - {lat_deg: 55.556493899011, lon_deg: 9.472955222674, altitude_m: 60}
      - {lat_deg: 55.560772780031, lon_deg: 9.469421045602, altitude_m: 80}
      - {lat_deg: 55.571128233980, lon_deg: 9.467951534842, altitude_m: 100}
      - {lat_deg: 55.580699042913, lon_deg: 9.468063130546, altitude_m: 100}
      - {lat_deg: 55.595678117696, lon_deg: 9.469625061952, altitude_m: 100}
      - {lat_deg: 55.609464552686, lon_deg: 9.467568767644, altitude_m: 100}
      - {lat_deg: 55.622126964138, lon_deg: 9.457714905384, altitude_m: 100}
      - {lat_deg: 55.640033838008, lon_deg: 9.450405736055, altitude_m: 100}
      - {lat_deg: 55.653584519126, lon_deg: 9.455903118340, altitude_m: 100}
      - {lat_deg: 55.671544872137, lon_deg: 9.462502164140, altitude_m: 100}
      - {lat_deg: 55.689231538618, lon_deg: 9.443633439260, altitude_m: 100}
      - {lat_deg: 55.695241051100, lon_deg: 9.432198928936, altitude_m: 100}
      - {lat_deg: 55.701426874904, lon_deg: 9.424480457267, altitude_m: 100}
      - {lat_deg: 55.712808999641, lon_deg: 9.419787857672, altitude_m: 100}
      - {lat_deg: 55.721262024323, lon_deg: 9.424097473257, altitude_m: 100}
      - {lat_deg: 55.729548739524, lon_deg: 9.436538591473, altitude_m: 100}
      - {lat_deg: 55.739473049343, lon_deg: 9.448720466326, altitude_m: 100}
      - {lat_deg: 55.754043339766, lon_deg: 9.460182361401, altitude_m: 100}
      - {lat_deg: 55.769330749294, lon_deg: 9.460182360621, altitude_m: 100}
      - {lat_deg: 55.783061055668, lon_deg: 9.463099739267, altitude_m: 100}
      - {lat_deg: 55.796303809176, lon_deg: 9.462284853005, altitude_m: 100}
      - {lat_deg: 55.812623312168, lon_deg: 9.457191361399, altitude_m: 100}
      - {lat_deg: 55.829171660912, lon_deg: 9.453610115704, altitude_m: 100}
      - {lat_deg: 55.844880820540, lon_deg: 9.450562706138, altitude_m: 100}
      - {lat_deg: 55.857056359990, lon_deg: 9.446506570546, altitude_m: 100}
      - {lat_deg: 55.872292575249, lon_deg: 9.446434322188, altitude_m: 100}
      - {lat_deg: 55.890727301460, lon_deg: 9.453352909541, altitude_m: 100}
      - {lat_deg: 55.912650991875, lon_deg: 9.461405525529, altitude_m: 100}
      - {lat_deg: 55.942643730522, lon_deg: 9.469745001365, altitude_m: 100}
      - {lat_deg: 55.969530410357, lon_deg: 9.479280816704, altitude_m: 100}
      - {lat_deg: 56.017601083823, lon_deg: 9.466256699438, altitude_m: 100}
      - {lat_deg: 56.057808129637, lon_deg: 9.480695780839, altitude_m: 100}
      - {lat_deg: 56.087703424994, lon_deg: 9.473621132251, altitude_m: 100}
      - {lat_deg: 56.114624114342, lon_deg: 9.451205789754, altitude_m: 100}
      - {lat_deg: 56.133894803581, lon_deg: 9.429811971342, altitude_m: 100}
      - {lat_deg: 56.156304535315, lon_deg: 9.424143409130, altitude_m: 100}
      - {lat_deg: 56.168864836335, lon_deg: 9.430687257542, altitude_m: 100}
      - {lat_deg: 56.184127386842, lon_deg: 9.439530367466, altitude_m: 100}
      - {lat_deg: 56.207690305472, lon_deg: 9.449741685742, altitude_m: 100}
      - {lat_deg: 56.234891586695, lon_deg: 9.490194574182, altitude_m: 100}
      - {lat_deg: 56.259444632292, lon_deg: 9.518195370221, altitude_m: 100}
      - {lat_deg: 56.287405200628, lon_deg: 9.538855144080, altitude_m: 100}
      - {lat_deg: 56.316228368282, lon_deg: 9.543671729848, altitude_m: 100}
      - {lat_deg: 56.330044984775, lon_deg: 9.551193442068, altitude_m: 100}
      - {lat_deg: 56.346184198871, lon_deg: 9.557743379279, altitude_m: 100}
      - {lat_deg: 56.361723383614, lon_deg: 9.560967098869, altitude_m: 100}
      - {lat_deg: 56.387649271489, lon_deg: 9.565681966600, altitude_m: 100}
      - {lat_deg: 56.409898900464, lon_deg: 9.568224728466, altitude_m: 100}
      - {lat_deg: 56.467734298736, lon_deg: 9.553529311465, altitude_m: 100}
      - {lat_deg: 56.524526113619, lon_deg: 9.547828241131, altitude_m: 100}
      - {lat_deg: 56.580764311815, lon_deg: 9.574936605005, altitude_m: 100}
      - {lat_deg: 56.648393997396, lon_deg: 9.588440791549, altitude_m: 100}
      - {lat_deg: 56.694146568537, lon_deg: 9.591645889909, altitude_m: 100}
      - {lat_deg: 56.754781558791, lon_deg: 9.598422967079, altitude_m: 100}
      - {lat_deg: 56.827334617828, lon_deg: 9.674385020774, altitude_m: 100}
      - {lat_deg: 56.900797285025, lon_deg: 9.695550478188, altitude_m: 100}
      - {lat_deg: 56.947371874912, lon_deg: 9.698767611715, altitude_m: 100}
      - {lat_deg: 56.970595106677, lon_deg: 9.733897626722, altitude_m: 100}
      - {lat_deg: 56.991496077850, lon_deg: 9.760649326777, altitude_m: 80}
      - {lat_deg: 57.013003165267, lon_deg: 9.762891470667, altitude_m: 60}
      - {lat_deg: 57.024691896377, lon_deg: 9.772740225473, altitude_m: 60}
      - {lat_deg: 57.042973948529, lon_deg: 9.783842662825, altitude_m: 40}
      - {lat_deg: 57.047911099505, lon_deg: 9.800979436634, altitude_m: 40}
      - {lat_deg: 57.046613711923, lon_deg: 9.818299119874, altitude_m: 40}
      - {lat_deg: 57.044711999436, lon_deg: 9.837013427784, altitude_m: 20}
      - {lat_deg: 57.043000539486, lon_deg: 9.855678708563, altitude_m: 0}
    airspeed_mps: 21
    turn_rate_deg_s: 20
