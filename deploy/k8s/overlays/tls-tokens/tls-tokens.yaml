# JSON 6902 patch of the base Deployment: the Secrets mounted read-only, the server's flags for them, and the probes
# made `quadify health` over TLS (Kubernetes' own gRPC probes speak plaintext only). Health needs no token.
- op: add
  path: /spec/template/spec/containers/0/args/-
  value: --tls-cert=/etc/quadify/tls/tls.crt
- op: add
  path: /spec/template/spec/containers/0/args/-
  value: --tls-key=/etc/quadify/tls/tls.key
- op: add
  path: /spec/template/spec/containers/0/args/-
  value: --auth-token-file=/etc/quadify/tokens/tokens
- op: add
  path: /spec/template/spec/volumes
  value:
    - name: tls
      secret:
        secretName: quadify-tls
        defaultMode: 0444
    - name: tokens
      secret:
        secretName: quadify-tokens
        defaultMode: 0444
- op: add
  path: /spec/template/spec/containers/0/volumeMounts
  value:
    - name: tls
      mountPath: /etc/quadify/tls
      readOnly: true
    - name: tokens
      mountPath: /etc/quadify/tokens
      readOnly: true
- op: replace
  path: /spec/template/spec/containers/0/readinessProbe
  value:
    exec:
      command: ["/usr/local/bin/quadify", "health", "--server", "localhost:50051", "--tls-ca",
                "/etc/quadify/tls/ca.crt", "--timeout", "4"]
    periodSeconds: 5
    failureThreshold: 2
    timeoutSeconds: 5
- op: replace
  path: /spec/template/spec/containers/0/livenessProbe
  value:
    exec:
      command: ["/usr/local/bin/quadify", "health", "--server", "localhost:50051", "--tls-ca",
                "/etc/quadify/tls/ca.crt", "--timeout", "4"]
    periodSeconds: 10
    failureThreshold: 3
    timeoutSeconds: 5
