flux = 'brey'; lawname = 'Brey'; fignum = '2'; outname = 'fig2_profiles_brey.png'
if (!exists("src")) src = 'examples/figures'
load src.'/profiles.gp'
