#!/bin/sh
# gl_versions.sh TEXBENCH OUTDIR - the gl backend on older contexts (Mesa's
# version overrides stand in for machines that stop at 3.3 or 4.1): the
# shaders are adapted and still pass; a context without the extension the
# adapted shaders need makes the case NOT_SUPPORTED with the reason.
set -u
tb=$1
out=$2
fails=0
for v in 3.3:330 4.1:410; do
	MESA_GL_VERSION_OVERRIDE=${v%:*} MESA_GLSL_VERSION_OVERRIDE=${v#*:} \
		"$tb" run --backend gl filters:min=linear_mipmap_linear --frames 2 --out "$out/$v" --quiet >/dev/null 2>&1
	if python3 -c "import json,sys; d=json.load(open(sys.argv[1])); c=d['cases'][0]; \
		sys.exit(0 if d['backends'][0]['caps']['api_version'].startswith(sys.argv[2]) and c['status'] in ('PASS','QUALITY_WARNING') else 1)" \
		"$out/$v/results.json" "${v%:*}"; then
		echo "ok   GL ${v%:*}: filters conformant"
	else
		echo "FAIL GL ${v%:*}"
		fails=$((fails + 1))
	fi
done
MESA_GL_VERSION_OVERRIDE=3.3 MESA_GLSL_VERSION_OVERRIDE=330 MESA_EXTENSION_OVERRIDE=-GL_ARB_shading_language_420pack \
	"$tb" run --backend gl filters:min=linear --frames 2 --out "$out/no420" --quiet >/dev/null 2>&1
if python3 -c "import json,sys; c=json.load(open(sys.argv[1]))['cases'][0]; \
	sys.exit(0 if c['status']=='NOT_SUPPORTED' and 'GL_ARB_shading_language_420pack' in c['reason'] else 1)" "$out/no420/results.json"; then
	echo "ok   GL 3.3 without 420pack: NOT_SUPPORTED naming the extension"
else
	echo "FAIL GL 3.3 without 420pack"
	fails=$((fails + 1))
fi
test "$fails" -eq 0
