#!/usr/bin/env python3
# Generates the bad-input matrix cases (issue 9) into tests/cli/cases (run from the repository root:
# python3 tests/cli/gen_bad_matrix.py BUILD/dampspec). Each case's expected exit status, the text its
# one-line message must contain (naming the option) and what must (not) be on disk afterwards are
# stated here; the generator runs it once and writes it only if all of that holds, reporting a MISMATCH
# otherwise. Existing cases are left alone (EXISTS). No block-device case: CI machines may have none.
import os, subprocess, sys
B = sys.argv[1]; CASES = 'tests/cli/cases'
OUT = '/tmp/dampspec_gen_bad_matrix'
cases = []
def c(name, args, status, needle, absent=(), exists=(), note=''):
    cases.append((name, args, status, needle, absent, exists, note))
X = '@OUT@/x.csv'
sim = "simulate --step 0.05 --csv " + X
# non-finite values for every option class
for opt, cls in (('ms','mass'),('ks','spring'),('cs','damping'),('ct','tyre damping'),('duration','time'),('rate','rate')):
    for v, tag in (('nan','nan'),('inf','inf'),('-inf','neg_inf'),('1e999','overflow')):
        c(f'bad_{opt}_{tag}', f'{sim} --{opt} {v}', 2, f'--{opt} = {v}', [X], note=f'{cls}: non-finite {v}')
for v, tag in (('nan','nan'),('inf','inf')):
    c(f'bad_step_{tag}', f'simulate --step {v} --csv {X}', 2, f'--step = {v}', [X])
    c(f'bad_amplitude_{tag}', f'simulate --sweep 0.5:10:2 --amplitude {v} --csv {X}', 2, f'--amplitude = {v}', [X])
    c(f'bad_velocity_{tag}', f'simulate --sweep 0.5:10:2 --velocity {v} --csv {X}', 2, f'--velocity = {v}', [X])
    c(f'bad_sweep_{tag}_end', f'simulate --sweep 0.5:{v}:2 --velocity 0.1 --csv {X}', 2, f'--sweep = 0.5:{v}:2', [X])
    c(f'bad_rebound_knee_{tag}', f'{sim} --rebound 3000,1000,{v} --compression 1500', 2, f'--rebound = 3000,1000,{v}', [X])
    c(f'bad_fmax_{tag}', f'frf --fmin 1 --fmax {v} --points 10 --csv {X}', 2, '--fmax', [X])
# negative values
for opt in ('mu','kt','m1','ix','b1','speed'):
    model = {'mu':'quarter2','kt':'quarter2','m1':'half-roll','ix':'half-roll','b1':'half-roll','speed':'half-pitch'}[opt]
    c(f'bad_{opt}_negative', f'simulate --model {model} --step 0.05 --duration 0.5 --{opt} -1 --csv {X}', 2, f'--{opt} = -1', [X])
c('bad_duration_negative', f'{sim.replace("--duration 0.5 ","")} --duration -5', 2, '--duration = -5', [X])
c('bad_amplitude_negative', f'simulate --sweep 0.5:10:2 --amplitude -0.01 --csv {X}', 2, '--amplitude = -0.01', [X])
c('bad_sweep_negative_start', f'simulate --sweep -1:10:2 --velocity 0.1 --csv {X}', 2, '--sweep = -1:10:2', [X])
c('bad_compression_negative', f'{sim} --rebound 3000 --compression -1500', 2, '--compression = -1500', [X])
c('bad_fmin_negative', f'frf --fmin -1 --fmax 10 --points 10 --csv {X}', 2, '--fmin', [X])
# zero values
c('bad_rate_zero', f'{sim} --rate 0', 2, '--rate = 0', [X])
c('bad_velocity_zero', f'simulate --sweep 0.5:10:2 --velocity 0 --csv {X}', 2, '--velocity = 0', [X])
c('bad_sweep_zero_start', f'simulate --sweep 0:10:2 --velocity 0.1 --csv {X}', 2, '--sweep = 0:10:2', [X])
c('bad_sweep_zero_time', f'simulate --sweep 0.5:10:0 --velocity 0.1 --csv {X}', 2, '--sweep = 0.5:10:0', [X])
c('bad_rebound_knee_zero', f'{sim} --rebound 3000,1000,0 --compression 1500', 2, '--rebound = 3000,1000,0', [X])
c('bad_kt_zero', f'{sim} --kt 0', 2, '--kt = 0', [X])
c('bad_points_zero', f'frf --fmin 1 --fmax 10 --points 0 --csv {X}', 2, '--points', [X])
# absurd values (issue 9)
for opt, v, needle in (('ms','1e308','--ms: m_s = 1e+308 kg: outside the physical range'),
                       ('ms','1e-300','--ms: m_s = 1e-300 kg: outside the physical range'),
                       ('mu','1e-9','--mu: m_u = 1e-09 kg: outside the physical range'),
                       ('ks','1e300','--ks: k_s = 1e+300 N/m: outside the physical range'),
                       ('kt','1e20','--kt: k_t = 1e+20 N/m: outside the physical range'),
                       ('ct','1e300','--ct: c_t = 1e+300 N s/m: outside the physical range'),
                       ('cs','1e300','--cs = 1e300: outside the accepted range'),
                       ('step','1e300','--step = 1e300: outside the accepted range'),
                       ('step','1e-300','--step = 1e-300: outside the accepted range'),
                       ('duration','1e300','--duration = 1e300: outside the accepted range'),
                       ('rate','1e300','--rate = 1e300: outside the accepted range'),
                       ('ramp','1e300','--ramp = 1e300: outside the accepted range')):
    base = {'step': f'simulate --duration 0.5 --csv {X}', 'duration': f'simulate --step 0.05 --csv {X}'}.get(opt, f'simulate --step 0.05 --duration 0.5 --csv {X}')
    tag = 'huge' if 'e3' in v or 'e2' in v else 'tiny'
    c(f'bad_{opt}_{tag}', f'{base} --{opt} {v}', 2, needle, [X], note='absurd value')
c('bad_amplitude_huge', f'simulate --sweep 0.5:10:2 --amplitude 1e3 --csv {X}', 2, '--amplitude = 1e3: outside the accepted range', [X])
c('bad_velocity_huge', f'simulate --sweep 0.5:10:2 --velocity 1e6 --csv {X}', 2, '--velocity = 1e6: outside the accepted range', [X])
c('bad_sweep_end_huge', f'simulate --sweep 0.5:1e9:2 --velocity 0.1 --csv {X}', 2, '--sweep = 0.5:1e9:2: outside the accepted range', [X])
c('bad_rebound_slope_huge', f'{sim} --rebound 1e12 --compression 1500', 2, '--rebound = 1e12: low-speed slope LS = 1e12 outside the accepted range', [X])
c('bad_compression_knee_tiny', f'{sim} --rebound 3000 --compression 1500,800,1e-300', 2, '--compression = 1500,800,1e-300: knee velocity KNEE = 1e-300 outside', [X])
c('bad_m_half_roll_huge', f'simulate --model half-roll --step 0.05 --duration 0.5 --m 1e30 --csv {X}', 2, '--m: m = 1e+30 kg: outside the physical range', [X])
c('bad_b1_half_roll_huge', f'simulate --model half-roll --step 0.05 --duration 0.5 --b1 1e9 --csv {X}', 2, '--b1: b_1 = 1e+09 m: outside the physical range', [X])
c('bad_speed_half_pitch_huge', f'simulate --model half-pitch --step 0.05 --duration 0.5 --speed 1e9 --csv {X}', 2, '--speed: speed = 1e+09 m/s: outside the physical range', [X])
# malformed numbers
for v, tag in (('4,5','comma'),('1e','dangling_exponent'),('.','lone_point'),('1..2','two_points'),('+-5','two_signs'),
               ('1e5e5','two_exponents'),('400kg','unit_suffix'),('1_000','underscore'),('0x1p3','hex_float'),('4 00','space')):
    c(f'bad_ms_malformed_{tag}', f'{sim} --ms "{v}"', 2, f'--ms = {v}', [X])
c('bad_ms_empty', f'{sim} --ms=', 2, '--ms', [X])
c('bad_ms_unicode_minus', f'{sim} --ms −400', 2, '--ms = −400', [X])
c('bad_rate_malformed', f'{sim} --rate 1k', 2, '--rate = 1k', [X])
c('bad_points_negative', f'frf --fmin 1 --fmax 10 --points -5 --csv {X}', 2, '--points', [X])
c('bad_substeps_malformed', f'{sim} --substeps 2.5', 2, '--substeps = 2.5', [X])
# conflicting and repeated flags
c('bad_step_given_twice', f'simulate --step 0.05 --step 0.1 --csv {X}', 2, '--step given twice', [X])
c('bad_rate_given_twice', f'{sim} --rate 1000 --rate=2000', 2, '--rate given twice', [X])
c('bad_csv_given_twice', f'{sim} --csv @OUT@/y.csv', 2, '--csv given twice', [X, '@OUT@/y.csv'])
c('bad_model_given_twice', f'{sim} --model quarter1 --model quarter2', 2, '--model given twice', [X])
c('bad_profile_and_step', f'simulate --profile @CASES@/data/bump_profile.csv --step 0.05 --csv {X}', 2, '--profile and --step are alternatives', [X])
c('bad_table_and_cs', f'{sim} --damper-table @CASES@/data/linear_dyno.csv --cs 2000', 2, '--damper-table and --cs are alternatives', [X])
c('bad_compare_json_with_value', f'frf --fmin 1 --fmax 10 --points 5 --json=1', 2, '--json takes no value')
# files: empty, binary, huge, unreadable, special
c('bad_table_empty', f'{sim} --damper-table @CASES@/data/empty.csv', 2, '--damper-table', [X])
c('bad_table_header_only', f'{sim} --damper-table @CASES@/data/header_only_dyno.csv', 2, '--damper-table', [X])
c('bad_table_binary', f'{sim} --damper-table @CASES@/data/binary_dyno.csv', 2, 'line contains a NUL byte', [X])
c('bad_table_dev_zero', f'{sim} --damper-table /dev/zero', 2, '--damper-table: /dev/zero:1: line contains a NUL byte', [X])
c('bad_table_is_a_folder', f'{sim} --damper-table @CASES@/data', 2, 'is a folder: must be a text file', [X])
c('bad_table_unreadable', f'{sim} --damper-table /proc/self/mem', 2, "--damper-table: cannot read '/proc/self/mem'", [X])
c('bad_profile_empty', f'simulate --profile @CASES@/data/empty.csv --csv {X}', 2, '--profile', [X])
c('bad_profile_long_line', f'simulate --profile @CASES@/data/long_line_profile.csv --csv {X}', 2, 'line longer than 65536 bytes', [X])
c('bad_profile_dev_zero', f'simulate --profile /dev/zero --csv {X}', 2, '--profile: /dev/zero:1: line contains a NUL byte', [X])
c('bad_profile_huge', f'simulate --profile /dev/urandom --csv {X}', 2, '--profile', [X])
c('bad_study_empty', 'run @CASES@/data/empty_study.yaml -o @OUT@/o --quiet', 2, 'empty_study.yaml', ['@OUT@/o'])
c('bad_study_binary', 'run @CASES@/data/binary_study.yaml -o @OUT@/o --quiet', 2, 'line contains a NUL byte', ['@OUT@/o'])
c('bad_study_dev_zero', 'run /dev/zero -o @OUT@/o --quiet', 2, 'study file: /dev/zero:1: line contains a NUL byte', ['@OUT@/o', '@OUT@/o.lock'])
c('bad_study_is_a_folder', 'run @CASES@/data -o @OUT@/o --quiet', 2, 'is a folder', ['@OUT@/o'])
# output targets: read-only, full, special
c('bad_csv_read_only_proc', 'simulate --step 0.05 --duration 0.5 --csv /proc/dampspec.csv', 2, "--csv /proc/dampspec.csv: the folder '/proc' is not writable", ['/proc/dampspec.csv'])
c('bad_csv_full_device', 'frf --fmin 1 --fmax 10 --points 200 --csv /dev/full', 1, "--csv: cannot write '/dev/full': No space left on device", ['/dev/full.tmp'], ['/dev/full'])
c('bad_csv_dangling_link', f'simulate --step 0.05 --duration 0.5 --csv @CASES@/data/dangling_link.csv', 2, 'is a symbolic link to a missing file', ['@CASES@/data/no_such_target.csv'])
c('bad_csv_empty_name', 'simulate --step 0.05 --duration 0.5 --csv=', 2, '--csv needs a file name')
c('bad_vary_csv_is_a_folder', 'vary --param cs=1000:3000:3 --csv @OUT@', 2, 'is a folder')
c('bad_run_output_is_a_device', 'run @CASES@/data/modes_only_study.yaml -o /dev/null --quiet', 2, "output '/dev/null' exists and is not a folder", ['/dev/null.lock'], ['/dev/null'])

root = os.getcwd()
made = bad = 0
for name, args, status, needle, absent, exists, note in cases:
    if os.path.exists(f'{CASES}/{name}.args'):
        print('EXISTS', name); continue
    subprocess.run(['rm', '-rf', OUT]); os.makedirs(OUT)
    sub = lambda t: t.replace('@OUT@', OUT).replace('@CASES@', f'{root}/{CASES}').replace('@DATA@', f'{root}/tests')
    import shlex
    argv = [sub(a) for a in shlex.split(args)]
    r = subprocess.run([B] + argv, capture_output=True, text=True, errors='replace', timeout=60)
    lines = r.stderr.strip('\n').split('\n')
    ok = r.returncode == status and len(lines) == 1 and lines[0].startswith('dampspec: error: ') and sub(needle) in lines[0]
    ok = ok and all(not os.path.lexists(sub(a)) for a in absent) and all(os.path.lexists(sub(e)) for e in exists)
    if not ok:
        bad += 1
        print('MISMATCH', name, r.returncode, repr(r.stderr[:300])); continue
    with open(f'{CASES}/{name}.args', 'w') as f:
        f.write(f'# bad-input matrix (issue 9){": " + note if note else ""}\n{args}\n')
    with open(f'{CASES}/{name}.status', 'w') as f:
        f.write(f'{status}\n')
    with open(f'{CASES}/{name}.stderr', 'w') as f:
        f.write(f'{needle}\n')
    if absent:
        with open(f'{CASES}/{name}.absent', 'w') as f:
            f.write(''.join(a + '\n' for a in absent))
    if exists:
        with open(f'{CASES}/{name}.exists', 'w') as f:
            f.write(''.join(e + '\n' for e in exists))
    made += 1
print('made', made, 'mismatched', bad, 'of', len(cases))
