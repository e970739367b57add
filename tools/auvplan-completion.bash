# bash completion for auvplan (installed as share/bash-completion/completions/auvplan).
_auvplan() {
  local cur prev sub
  cur="${COMP_WORDS[COMP_CWORD]}"
  prev="${COMP_WORDS[COMP_CWORD-1]}"
  sub="${COMP_WORDS[1]}"
  local subcommands="plan evaluate export field profiles sample mpi-noop"
  if [[ ${COMP_CWORD} -eq 1 ]]; then
    COMPREPLY=($(compgen -W "${subcommands} --help --version --formats" -- "${cur}"))
    return
  fi
  case "${prev}" in
    --algorithm) COMPREPLY=($(compgen -W "astar dijkstra" -- "${cur}")); return ;;
    --executor) COMPREPLY=($(compgen -W "serial threads mpi hybrid" -- "${cur}")); return ;;
    --level) COMPREPLY=($(compgen -W "profiles expansion missions" -- "${cur}")); return ;;
    --lookahead-mode) COMPREPLY=($(compgen -W "batch window" -- "${cur}")); return ;;
    --sectors) COMPREPLY=($(compgen -W "1 2 3 4" -- "${cur}")); return ;;
    --refine) COMPREPLY=($(compgen -W "on off" -- "${cur}")); return ;;
    -o|--output|--current|--previous|--export) COMPREPLY=($(compgen -f -- "${cur}")); return ;;
  esac
  local options
  case "${sub}" in
    plan) options="-o --output --json --algorithm --executor --workers --threads --level --lookahead
                   --lookahead-mode --idle --depart-window --worker-timeout --from --at --previous --current -q --quiet
                   --progress --spacing --sectors --refine --max-labels --scenario --export --max-waypoints
                   --help" ;;
    evaluate) options="--straight --profile --at --guidance -o --output --json --export --max-waypoints --help" ;;
    export) options="--max-waypoints --help" ;;
    field) options="--variable --json --help" ;;
    profiles) options="--json --help" ;;
    sample) options="-o --output --times --band --nx --ny --help" ;;
  esac
  if [[ "${cur}" == -* ]]; then
    COMPREPLY=($(compgen -W "${options}" -- "${cur}"))
  else
    COMPREPLY=($(compgen -f -- "${cur}"))
  fi
}
complete -o filenames -F _auvplan auvplan
