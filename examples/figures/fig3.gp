flux = 'jenkins'; lawname = 'Jenkins'; fignum = '3'; outname = 'fig3_profiles_jenkins.png'
if (!exists("src")) src = 'examples/figures'
load src.'/profiles.gp'
