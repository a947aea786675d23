# The job store's URL (docs/service.md): copy to secret.yaml, fill in, apply.
# railvibd reads it as RAILVIBD_STORE; the workers hand it to their job
# processes in the environment (never on a command line).
apiVersion: v1
kind: Secret
metadata:
  name: railvib-store
type: Opaque
stringData:
  url: postgresql://railvib:CHANGE-ME@postgres.example.internal:5432/railvib?sslmode=verify-full
