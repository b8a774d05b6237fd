#!/usr/bin/env bash
# Regenerates the pictures in docs/pictures/ from the bundled data with the built tools:
#   docs/make_pictures.sh [BUILD_DIR]      (default build; needs bsfit, bsfibres, bsrender)
# bsrender starts its own Xvfb when there is no display.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
bin="$(cd "${1:-$root/build}" && pwd)/tools"
data="$root/data"
out="$here/pictures"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"

# The contour soleus (data/soleus-contours.json), coloured by det J: positive everywhere (no fold),
# falling to 0 only on the axis u = 0, which the end caps reach.
"$bin/bsfit" "$data/soleus-contours.json" -o "$tmp/soleus.json" --quiet
"$bin/bsrender" "$tmp/soleus.json" --camera 330,260,-60,0,0,120,0,1,0 \
  --color JacobianDeterminant --size 640,400 -o "$out/soleus-contours.png"

# The fibre-set soleus (data/soleus-fibres.json, three regions) with 400 Sobol fibres traced by
# bsfibres, coloured by their pennation angle to the line of action.
"$bin/bsfit" "$data/soleus-fibres.json" -o "$tmp/soleus-fibres.json" --quiet --allow-folds
"$bin/bsfibres" "$tmp/soleus-fibres.json" -n 400 --seeds sobol -o "$tmp/fibres.vtp" > /dev/null
"$bin/bsrender" "$tmp/soleus-fibres.json" "$tmp/fibres.vtp" --view posterior \
  --color PennationAngle:0 --size 640,400 -o "$out/soleus-fibres.png"

# The profile-curve muscle sketched on two bones (data/profile-example), seen from the side.
pe="$data/profile-example"
"$bin/bsfit" "$pe/profiles.json" -o "$tmp/sketched.json" --quiet
"$bin/bsrender" "$pe/upper.obj" "$pe/lower.obj" "$tmp/sketched.json" --view lateral \
  --size 320,480 -o "$out/profile-example.png"

# bssketch's window on the same example (its profiles loaded, the control lattice shown), replayed
# off screen: the key "l" is the only event.
printf '# StreamVersion 1.1\nKeyPressEvent 0 0 0 108 1 l\n' > "$tmp/keys.txt"
"$bin/bssketch" --profiles "$pe/profiles.json" --view lateral --size 480,560 --play "$tmp/keys.txt" \
  --save "$tmp/unused.json" --screenshot "$out/bssketch.png" 2> /dev/null

# The fibre-set soleus placed along gait2392's soleus_r path (bsosim --path-from --placed), in
# the tibia frame of the posed bones of ../shared/data/opensim-bones (drawn only where that exists).
shared="$root/../shared/data"
if [ -f "$shared/opensim-gait2392/gait2392_millard2012muscle.osim" ]; then
  "$bin/bsosim" "$shared/opensim-gait2392/gait2392_millard2012muscle.osim" \
    --solid "$tmp/soleus-fibres.json" --path-from soleus_r --name soleus_fs \
    --placed "$tmp/soleus-fibres-placed.json" --solid-frame tibia_r > /dev/null
  bones=("$shared"/opensim-bones/{tibia,fibula,talus,foot}.obj)
  "$bin/bsrender" "$tmp/soleus-fibres-placed.json" "${bones[@]}" --view posterior --size 300,480 \
    -q -o "$out/soleus-fibres-gait2392-posterior.png"
  "$bin/bsrender" "$tmp/soleus-fibres-placed.json" "${bones[@]}" --view lateral --size 300,480 \
    -q -o "$out/soleus-fibres-gait2392-lateral.png"
fi

# The four muscles of the shared TotalSegmentator segmentation at once (bsfit --labels, names from
# TotalSegmentator's class map), seen from behind and from above in the image's RAS frame.
seg="$shared/totalsegmentator-abdomen/example_seg.nii.gz"
if [ -f "$seg" ]; then
  printf 'index,name,r,g,b\n86,autochthon_left,230,120,60\n87,autochthon_right,60,120,230\n88,iliopsoas_left,200,60,200\n89,iliopsoas_right,60,200,120\n' \
    > "$tmp/total.csv"
  "$bin/bsfit" "$seg" --labels 86-89 --label-names "$tmp/total.csv" -o "$tmp/trunk.json" -q
  "$bin/bsrender" "$tmp/trunk.json" --view posterior --size 560,320 -q \
    -o "$out/totalsegmentator-muscles-posterior.png"
  "$bin/bsrender" "$tmp/trunk.json" --view superior --size 560,320 -q \
    -o "$out/totalsegmentator-muscles-superior.png"
fi

ls -l "$out"
