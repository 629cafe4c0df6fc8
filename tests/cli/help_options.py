#!/usr/bin/env python3
"""help_options.py: every option a command's --help lists is one the command takes, and `dampspec help
models|dampers|inputs` list the shared options: for each command, each --name in its help is given to it
(with a sample value) and must not be answered "unknown option" or "does not apply".
Usage: help_options.py DAMPSPEC | --self-test [DAMPSPEC]. Exit 0 when clean, 1 listing each listed-but-refused option."""
import re
import subprocess
import sys

COMMANDS = 'modes frf simulate sweep doe compare match vary design run init damper road weighting'.split()
SWITCHES = {'json', 'gravity', 'lift-off', 'quasi-linear', 'center', 'verify', 'keep-body', 'quiet',
            'histories', 'force', 'help'}
TOPICS = ['models', 'dampers', 'inputs']


def listed(text):
    """The option names (without --) a help text mentions, in order, once each."""
    seen = []
    for name in re.findall(r'(?<![\w-])--([a-z][a-z0-9-]*)', text):
        if name not in seen and name != 'name':  # "--name=value" describes the form, not an option
            seen.append(name)
    return seen


def refused(dampspec, cmd, name):
    """The error line when cmd refuses --name (given a sample value), else None. An unknown option
    follows it so that nothing runs: a command that takes --name stops at the sentinel instead."""
    args = [dampspec, cmd, '--' + name] + ([] if name in SWITCHES else ['1']) + ['--zz-sentinel']
    r = subprocess.run(args, capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    for line in r.stderr.splitlines():
        if "unknown option '--%s'" % name in line or '--%s does not apply' % name in line:
            return line
    return None


def check(dampspec):
    bad = []
    for cmd in COMMANDS:
        text = subprocess.run([dampspec, cmd, '--help'], capture_output=True, text=True).stdout
        for name in listed(text):
            why = refused(dampspec, cmd, name)
            if why is not None:
                bad.append('%s --help lists --%s: %s' % (cmd, name, why))
    for topic in TOPICS:
        r = subprocess.run([dampspec, 'help', topic], capture_output=True, text=True)
        if r.returncode != 0 or len(listed(r.stdout)) < 3:
            bad.append('dampspec help %s: exit %d, %d options listed' % (topic, r.returncode, len(listed(r.stdout))))
    return bad


def self_test():
    """listed() finds options and skips the form line; a refused option is reported."""
    names = listed('  --fmin HZ --fmax=HZ [--json] Every option also takes the form --name=value; a-b--c')
    assert names == ['fmin', 'fmax', 'json'], names
    if len(sys.argv) > 2:
        # a refused option is caught: match refuses --csv, and no command takes --zz-none
        assert refused(sys.argv[2], 'match', 'csv') is not None
        assert refused(sys.argv[2], 'modes', 'zz-none') is not None
        assert refused(sys.argv[2], 'frf', 'fmin') is None
    return 0


def main():
    if sys.argv[1] == '--self-test':
        return self_test()
    bad = check(sys.argv[1])
    for line in bad:
        print(line)
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
