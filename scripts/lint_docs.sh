#!/usr/bin/env bash
# Words of the product only: fails when a tracked file names a path outside the repository, an
# issue number, or the people and the process that made it. One line per hit on stdout,
# "file:line: reason: matched text", then a count on stderr.
#
#   scripts/lint_docs.sh [ROOT]        ROOT: a git checkout (default: this repository)
#
# Exit status: 0 no hit; 1 hits (or a bad allow-list entry); 2 usage; 77 ROOT is not a git checkout
# (a source tarball: nothing to list).
#
# Files: every file `git ls-files` lists in ROOT, text only (a file with a NUL byte is skipped), except
#   - the parsers' inputs: fuzz/corpus/, fuzz/regressions/, fuzz/dict/ (bytes chosen by the fuzzer);
#   - third-party data copied verbatim: files under data/ other than *.md and *.json;
#   - the lint's own files (this script, scripts/lint_docs.allow, tests/scripts/lint_test.sh),
#     which spell out the patterns they look for.
#
# Rules. A "token start" is the start of a line or a position after a blank, a quote, a backtick or
# one of = ( [ < > { , ; | . A string joined to a folder the program chose (`dir + "/tmp/x"`,
# `SOURCE_DIR "/tmp/x"`, `${ROOT}/../x`, `$(dirname "$0")/../..`) is a suffix, not a path, while
# `"/tmp/x"`, `(../x)` and ` /home/x` are paths.
#   outside path    An absolute path under a machine's own folders, with at least one component
#                   below it, at a token start: /home, /root, /work, /workspace, /mnt, /media,
#                   /scratch, /shared, /srv, /nfs, /Users, /tmp, /var/tmp; and a home path `~/x`.
#                   They name one machine's files. A mktemp template (a component with XXX in it,
#                   e.g. mktemp -d <tmp>/name-XXXXXX) names no file and is allowed. Platform paths
#                   (/usr, /bin, /etc, /proc, /dev, /opt, /var/lib, ...) are facts of the system
#                   and are allowed, as are folders made at run time (temp_directory_path, mktemp).
#   outside relative path
#                   A token that starts with ../ . In Markdown it is a link, read from the file's
#                   folder: a hit when it leaves ROOT or names no tracked file or folder. Anywhere
#                   else (code, comments, scripts, CMake, JSON) a path is written from the
#                   repository root, so a leading ../ always leaves it.
#   issue number    "issue 13", "issues 9", "issue #13", "PR 4", "pull request 4", "merge request 4",
#                   and "#12" alone at a token start (1 to 5 digits; "Route #1", the CVRPLIB
#                   solution format, is not one).
#   process word    Words about who made the product and how, with word boundaries:
#                   session(s); engineer(s); "shared machine" (also "shared 2-core machine", "the
#                   machine was shared"); "the lead", "lead's"; "another helper", "other helpers",
#                   "helper's"; reviewer(s), "review finding(s)", "code review"; worktree(s); the
#                   names of AI assistants. Product English such as "lead to" or "a helper
#                   function" does not match.
#
# Allow-list: ROOT/scripts/lint_docs.allow, lines "path | text": a hit on a line of that file that
# contains text is allowed (a genuine product use of a flagged word). Each entry, or group of
# entries, follows a comment saying why; an entry without one, or one that allows no hit, is a hit
# itself, so the list stays small and current.
set -euo pipefail

root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
if (($# > 1)) || [[ ! -d "$root" ]]; then
  echo "usage: scripts/lint_docs.sh [ROOT]" >&2
  exit 2
fi
if ! command -v git >/dev/null || ! git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "lint_docs: $root is not a git checkout; nothing to check" >&2
  exit 77
fi
root="$(git -C "$root" rev-parse --show-toplevel)"

read -r -d '' program <<'PERL' || true
use strict;
use warnings;

my $root = shift @ARGV;
my @files = do { local $/ = "\0"; my @f = <STDIN>; chomp @f; @f };
my (%tracked, %dirs);
for my $f (@files) {
  $tracked{$f} = 1;
  my $d = $f;
  $dirs{$d} = 1 while $d =~ s{/[^/]*$}{};
}
my %own = map { $_ => 1 } qw(scripts/lint_docs.sh scripts/lint_docs.allow tests/scripts/lint_test.sh);

my @hits;
my @allow;
my $allow_file = 'scripts/lint_docs.allow';
if (open my $in, '<', "$root/$allow_file") {
  my $why = 0;
  while (my $l = <$in>) {
    chomp $l;
    if ($l =~ /^\s*#/) { $why = 1; next; }
    if ($l =~ /^\s*$/) { $why = 0; next; }
    my ($path, $text) = split / \| /, $l, 2;
    if (!defined $text || $text eq '') {
      push @hits, "$allow_file:$.: allow-list entry is not \"path | text\": $l";
      next;
    }
    push @hits, "$allow_file:$.: allow-list entry without a comment above it saying why: $l" unless $why;
    push @allow, { path => $path, text => $text, line => $., used => 0 };
  }
  close $in;
}

my $start = qr/(?:^|(?<=[\s"'`=(\[<>{,;|]))/;
my $tail = qr/[^\s"'`)\]>,;|]*/;
my $machine = qr{/(?:home|root|work|workspace|mnt|media|scratch|shared|srv|nfs|Users|tmp|var/tmp)/};
my @words = (
  qr{\bsessions?\b}i,
  qr{\bengineers?\b}i,
  qr{\bshared(?:\s+[\w-]+)?\s+machines?\b|\bmachines?\s+(?:is|was|were)\s+shared\b}i,
  qr{\bthe\s+lead\b|\blead's}i,
  qr{\banother\s+helper\b|\bother\s+helpers\b|\bhelper's|\bhelpers'}i,
  qr{\breviewers?\b|\breview\s+findings?\b|\bcode\s+reviews?\b}i,
  qr{\bworktrees?\b}i,
  qr{\b(?:claude|chatgpt|copilot|anthropic)\b}i,
);

sub joined {    # the match at $at is a string literal joined to a folder: dir + "/x", SOURCE_DIR "/x"
  my ($line, $at) = @_;
  return substr($line, 0, $at) =~ /(?:\+|\b[A-Z][A-Z0-9_]+)\s*"$/;
}

sub resolves_inside {    # a ../ path of a Markdown file: (leaves ROOT?, names a tracked path?)
  my ($file, $path) = @_;
  my @parts = split m{/}, $file;
  pop @parts;
  (my $p = $path) =~ s/#.*//;
  $p =~ s/[.:]+$//;
  for my $c (split m{/}, $p) {
    next if $c eq '' || $c eq '.';
    if ($c eq '..') {
      return (1, 0) unless @parts;
      pop @parts;
    } else {
      push @parts, $c;
    }
  }
  return (0, 1) if $p =~ /[*<>{}\$]/;    # a pattern, not one path
  my $target = join '/', @parts;
  return (0, $target eq '' || $tracked{$target} || $dirs{$target} ? 1 : 0);
}

for my $f (@files) {
  next if $own{$f};
  next if $f =~ m{^fuzz/(?:corpus|regressions|dict)/};
  next if $f =~ m{^data/} && $f !~ m{\.(?:md|json)$};
  my $full = "$root/$f";
  next unless -f $full;
  open my $in, '<', $full or next;
  my $text = do { local $/; <$in> };
  close $in;
  next if !defined $text || index($text, "\0") >= 0;
  my $markdown = $f =~ /\.md$/;
  my $n = 0;
  for my $line (split /\n/, $text) {
    $n++;
    my @found;
    while ($line =~ /$start($machine$tail)/g) {
      my ($m, $at) = ($1, $-[1]);
      $m =~ s/[.:]+$//;
      next if $m =~ m{^/(?:var/)?tmp/[^/]*XXX} || joined($line, $at);
      push @found, ['outside path', $m];
    }
    push @found, ['outside path', $1 =~ s/[.:]+$//r] while $line =~ /$start(~\/$tail)/g;
    while ($line =~ /$start((?:\.\.\/)+$tail)/g) {
      my ($m, $at) = ($1, $-[1]);
      $m =~ s/[.:]+$//;
      next if joined($line, $at);
      if (!$markdown) {
        push @found, ['outside relative path (paths are written from the repository root)', $m];
        next;
      }
      my ($leaves, $exists) = resolves_inside($f, $m);
      push @found, ['outside relative path (leaves the repository)', $m] if $leaves;
      push @found, ['relative path names no tracked file', $m] if !$leaves && !$exists;
    }
    push @found, ['issue number', $1] while $line =~ /\b(issues?\s*#?\d+|(?:PR|pull\s+request|merge\s+request)\s*#?\d+)\b/gi;
    while ($line =~ /(?:^|(?<=[\s(\[]))(#\d{1,5})\b/g) {
      my ($m, $at) = ($1, $-[1]);
      push @found, ['issue number', $m] unless substr($line, 0, $at) =~ /\bRoute\s*$/;
    }
    for my $w (@words) {
      push @found, ['process word', $&] while $line =~ /$w/g;
    }
    next unless @found;
    my $allowed = 0;
    for my $a (@allow) {
      if ($a->{path} eq $f && index($line, $a->{text}) >= 0) { $a->{used} = 1; $allowed = 1; }
    }
    next if $allowed;
    push @hits, "$f:$n: $_->[0]: $_->[1]" for @found;
  }
}
for my $a (@allow) {
  push @hits, "$allow_file:$a->{line}: allow-list entry allows no hit: $a->{path} | $a->{text}" unless $a->{used};
}
print "$_\n" for @hits;
printf STDERR "lint_docs: %d hit(s) in %d files checked\n", scalar(@hits), scalar(@files);
exit(@hits ? 1 : 0);
PERL

git -C "$root" ls-files -z | perl -e "$program" "$root"
